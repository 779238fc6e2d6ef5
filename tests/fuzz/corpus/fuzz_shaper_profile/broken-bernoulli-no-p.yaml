loss: {model: bernoulli}
