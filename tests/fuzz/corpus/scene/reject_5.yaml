#set events.C_pos.x=1
camera: {width: 240, height: 180, intrinsics: [200, 199, 132, 110]}
meshes: [{mesh: assets/plane.obj}]
events: {C_pos: 0.3}
trajectory: {type: shake, duration_s: .nan}
