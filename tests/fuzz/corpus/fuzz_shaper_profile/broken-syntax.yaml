budget: [1, 2
