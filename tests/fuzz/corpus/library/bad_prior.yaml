robot:
  name: R
actions:
  - name: a
    primitive: true
    prior: {mean: 1.5, strength: 2}
