# replay of a recording from the shared data folder
#set trajectory.start_s=0.5
camera: {width: 240, height: 180, intrinsics: [200, 199, 132, 110]}
meshes: [{mesh: assets/plane.obj, texture: "procedural:checker:3:256"}]
trajectory:
  type: replay
  file: ${GPEIO_SHARED_DATA}/trajectory.csv
  end_s: 4
  transform: {position: [0, 0, 1]}
