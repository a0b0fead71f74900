name: x
scenes: [basic]
duration_s: 1
methods: [ct-imu]
seeds: {first: 1, count: 0}
