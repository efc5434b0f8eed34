a.b={from: 0, to: 1e308, step: 1e-308}
sweep:
  case: c.yaml
  parameters: {a: {from: -1e308, to: 1e308, count: 10001}}
