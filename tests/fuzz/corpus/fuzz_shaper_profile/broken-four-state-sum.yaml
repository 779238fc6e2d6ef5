loss: {model: four_state, p13: 0.9, p14: 0.5}
