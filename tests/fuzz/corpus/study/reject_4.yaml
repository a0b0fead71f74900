name: x
scenes: [basic]
duration_s: 1
methods: [ct-imu]
seeds: [1]
sweeps: {events.no_such_key: [1, 2]}
