team: [1
robot: 1
