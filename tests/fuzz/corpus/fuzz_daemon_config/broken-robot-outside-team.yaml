team: 1
robot: 9
team_size: 5
transport: cyclonedds
