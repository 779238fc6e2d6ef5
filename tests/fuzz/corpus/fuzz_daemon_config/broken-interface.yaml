team: 1
robot: 1
transport: cyclonedds
interface: 300.1.1.1
topic: "bad topic"
