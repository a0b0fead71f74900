name: x
scenes: [basic]
duration_s: 1
methods: [ct-imu]
seeds: [1, 1]
