delay: {constant_ms: -1, pareto_shape: 2}
