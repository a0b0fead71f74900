# an override indexing a list with an index beyond any integer
#set meshes.99999999999999999999.scale=1
camera: {width: 240, height: 180, intrinsics: [200, 199, 132, 110]}
meshes: [{mesh: assets/plane.obj}]
trajectory: {type: shake, duration_s: 1}
