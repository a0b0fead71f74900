# circle, texture file, frames off
camera: {width: 32, height: 32, intrinsics: [30, 30, 16, 16]}
meshes: [{mesh: assets/plane.obj, texture: assets/texture.png, albedo: 0.5}]
frames: {enabled: false}
trajectory: {type: circle, centre: [0, 0, 1], radius: 0.5, look_at: [0, 0, 0], angular_speed: 1, duration_s: 3}
