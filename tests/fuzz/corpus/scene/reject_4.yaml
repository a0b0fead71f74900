camera: {width: 240, height: 180, intrinsics: [200, 199, 132, 110]}
meshes: [{mesh: assets/plane.obj}]
trajectory:
  type: spline
  waypoints: [{t_s: 0, position: [0, 0, 0]}, {t_s: 0, position: [1, 0, 0]}]
