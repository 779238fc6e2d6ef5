# Agent parameters (tacit-sim --agent-params): mode tacit with SPQR's forward jolly in defence,
# the paper's role targets, instead of tacit's jolly on the shot line (TaskParams::
# defend_jolly_gap, docs/coordination.md "Tasks and role targets"). docs/results.md, "Goals
# against", compares the two. Every other key keeps its default.
tasks:
  defend_jolly_gap: 0
