# Stress test: 40 % independent loss, drawn by every receiver on its own (a broadcast radio in a
# crowded hall), plus some jitter. SPL budget and size limits apply.
budget:
  enabled: true
  packets: 1200
size:
  limit_bytes: 128
  oversize: refuse
loss:
  model: bernoulli
  side: receiver
  probability: 0.4
delay:
  constant_ms: 10
  jitter_ms: 5
  distribution: uniform
  reorder: false
