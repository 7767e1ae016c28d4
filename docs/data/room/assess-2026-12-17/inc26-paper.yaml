domain: {name: incapacitated, regime: paper, assemblies: 1, seed: 100}
