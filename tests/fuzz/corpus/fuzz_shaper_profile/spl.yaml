# RoboCup SPL default: the GameController's limits plus mild, bursty loss and jitter typical of
# the venue WiFi. Load with tacit::load_shaper_profile(); every key is documented in
# docs/shaper.md. Probabilities are in [0, 1] (0.05 = 5 %), times in milliseconds.

budget:
  enabled: true
  packets: 1200          # per team per match, every send of every robot counts once

size:
  limit_bytes: 128       # SPL team message payload
  oversize: refuse       # the application must fit its message; truncation hides bugs

# Bursty loss, Gilbert-Elliott with netem's meaning (gemodel p r 1-h 1-k):
# good->bad 2 %, bad->good 30 % (bursts of ~3 packets), 80 % lost in bad, 1 % in good.
# Stationary loss = 0.0625 * 0.8 + 0.9375 * 0.01 ~= 5.9 %. Each receiver draws on its own.
loss:
  model: gilbert_elliott
  side: receiver
  p: 0.02
  r: 0.3
  one_minus_h: 0.8
  one_minus_k: 0.01

# 5 ms +- 3 ms (normal); a sender's packets stay in order (one radio, one queue).
delay:
  constant_ms: 5
  jitter_ms: 3
  distribution: normal
  reorder: false

duplicate: 0.0
corrupt: 0.0             # UDP checksums turn corruption into loss on a real network
