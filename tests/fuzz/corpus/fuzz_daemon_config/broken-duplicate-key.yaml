team: 1
team: 2
robot: 1
transport: cyclonedds
