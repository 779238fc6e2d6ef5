team: 1
robot: 1
transport: cyclonedds
seed: -1
tick_rate: .nan
