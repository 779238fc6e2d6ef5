team: 1
robot: 1
transport: cyclonedds
shaper_profile: .
