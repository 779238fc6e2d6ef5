duplicate: 5
