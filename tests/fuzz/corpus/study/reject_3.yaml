name: x
scenes: [basic]
duration_s: -1
methods: [ekf]
seeds: [1]
