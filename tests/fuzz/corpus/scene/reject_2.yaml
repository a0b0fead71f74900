camera: {width: -240, height: 180, intrinsics: [200, 199, 132, 110]}
meshes: [{mesh: assets/plane.obj}]
trajectory: {type: shake, duration_s: 1}
