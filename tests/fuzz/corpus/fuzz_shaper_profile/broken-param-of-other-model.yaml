loss: {model: none, p: 0.1}
