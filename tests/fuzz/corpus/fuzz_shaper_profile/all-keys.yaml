budget: {enabled: false, packets: 0}
size: {limit_bytes: 64, oversize: truncate}
rate: {bytes_per_second: 12500, overhead_bytes: 42}
queue_limit: 10
loss: {model: four_state, side: sender, p13: 0.1, p31: 0.7, p32: 0.2, p23: 0.5, p14: 0.05}
delay: {constant_ms: 2.5, jitter_ms: 1, distribution: paretonormal, pareto_shape: 3.5, reorder: true}
duplicate: 0.01
corrupt: 0.02
partitions:
  - {from: 1, to: 2}
  - {from: 3, to: 4, both_ways: true}
phases:
  - start_s: 0
    name: kickoff
    loss: {model: bernoulli, probability: 0.5}
  - start_s: 60
    delay: {constant_ms: 100, distribution: pareto}
    duplicate: 0.5
    corrupt: 0.1
    partitions: ~
  - start_s: 120.5
    loss: {model: gilbert_elliott, p: 0.1, r: 0.2, one_minus_h: 0.9, one_minus_k: 0.0}
    partitions: [{from: 5, to: 1}]
