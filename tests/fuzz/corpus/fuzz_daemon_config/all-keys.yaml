team: 7
robot: 3
team_size: 7
transport: cyclonedds
domain: 12
interface: 127.0.0.1
topic: tacit_team_7
shaper_profile: spl.yaml
mode: event-elvd
roles: [striker, supporter, defender1, jolly, libero, defender2]
tick_rate: 30.5
log_level: debug
match_duration: 600
team_budget: 1200
initial_pose: {x: -1.5, y: 2.25, heading: -3.1}
seed: 18446744073709551615
stats_file: /tmp/stats.json
