# tacitd config of robot 1 (the goalie) of team 1. Every key: docs/tacitd.md.
# Install as /etc/tacit/robot-1.yaml for the unit tacitd@1.service.
team: 1
robot: 1
team_size: 5
transport: cyclonedds        # cyclonedds | fastdds
domain: 0
interface: 127.0.0.1
shaper_profile: perfect.yaml
mode: tacit                  # fixed | event | event-vd | event-elvd | perfect | tacit
tick_rate: 30
log_level: info
match_duration: 1200
team_budget: 1200
initial_pose: {x: -4.2, y: 0.0, heading: 0.0}
