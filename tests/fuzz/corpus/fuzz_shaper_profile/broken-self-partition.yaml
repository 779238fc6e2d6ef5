partitions: [{from: 1, to: 1}]
