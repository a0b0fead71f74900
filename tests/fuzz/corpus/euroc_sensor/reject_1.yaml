sensor_type: camera
T_BS: {cols: 4, rows: 4, data: [1, 0, 0]}
