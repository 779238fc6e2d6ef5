# tacitd config of robot 3 of team 1. Every key: docs/tacitd.md.
# Install as /etc/tacit/robot-3.yaml for the unit tacitd@3.service.
team: 1
robot: 3
team_size: 5
transport: cyclonedds        # cyclonedds | fastdds
domain: 0
interface: 127.0.0.1
shaper_profile: /usr/local/share/tacit/shaper/spl.yaml  # absolute, or relative to this file
mode: tacit                  # fixed | event | event-vd | event-elvd | perfect | tacit
tick_rate: 30
log_level: info
match_duration: 1200
team_budget: 1200
initial_pose: {x: -1.5, y: 1.5, heading: 0.0}
