name: x
scenes: [missing]
duration_s: 1
methods: [ct-imu]
seeds: [1]
