# A match with a radio outage. Phase times are seconds since the shaper started (its first
# clock reading). Each phase replaces only the sections it names; the rest stays at the base
# values written at the top level.
#   0 - 60 s   clean (base values)
#   60 - 90 s  blackout: every packet lost
#   90 s -     40 % loss for the rest of the match
budget:
  enabled: true
  packets: 1200
size:
  limit_bytes: 128
loss:
  model: none
delay:
  constant_ms: 5
  jitter_ms: 2
  distribution: normal
  reorder: false
phases:
  - start_s: 60
    name: blackout
    loss: {model: bernoulli, side: receiver, probability: 1.0}
  - start_s: 90
    name: degraded
    loss: {model: bernoulli, side: receiver, probability: 0.4}
