domain: {name: incapacitated, assemblies: 1, seed: 100}
