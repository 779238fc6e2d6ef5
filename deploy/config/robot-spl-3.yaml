# tacitd config of robot 3 of team 33 on a RoboCup SPL field (docs/tacitd.md, "On an SPL field"):
# team messages as the SPL's UDP broadcasts, the GameController's game state and budget.
# Install as /etc/tacit/robot-3.yaml for the unit tacitd@3.service.
team: 33
robot: 3
team_size: 7
transport: spl-udp           # UDP broadcast on port 10000 + team, payload only
interface: 10.0.33.3         # the robot's address on the field network (10.0.<team>.<robot>)
spl_udp:
  broadcast_address: 10.0.255.255  # the field network's broadcast (ip addr: "brd")
  local_transport: cyclonedds      # DDS of the local topics (perception, role, status)
game_controller:
  enabled: true              # RoboCupGameControlData v18 on UDP 3838, return data to 3939
  timeout: 2.0               # s without control data: "lost", back to perception's state
domain: 0
shaper_profile: /usr/local/share/tacit/shaper/spl.yaml  # absolute, or relative to this file
mode: tacit
tick_rate: 30
log_level: info
match_duration: 1200
team_budget: 1200            # the GameController's messageBudget bounds it when known
initial_pose: {x: -1.5, y: 2.0, heading: 0.0}
