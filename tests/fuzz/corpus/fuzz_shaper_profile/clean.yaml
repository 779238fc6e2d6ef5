# Clean channel with the SPL limits: nothing is lost, delayed, duplicated or corrupted, but the
# team budget (1200 packets per match) and the 128-byte payload limit still apply.
budget:
  enabled: true
  packets: 1200
size:
  limit_bytes: 128
  oversize: refuse
loss:
  model: none
