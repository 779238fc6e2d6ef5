team: 1
robot: 1
transport: cyclonedds
roles: [striker, striker]
