# "Perfect communication" lower bound: no team budget, nothing lost or delayed. The payload
# limit stays at 128 bytes because the wire format (idl/tacit_team.idl) cannot carry more.
budget:
  enabled: false
size:
  limit_bytes: 128
  oversize: refuse
loss:
  model: none
