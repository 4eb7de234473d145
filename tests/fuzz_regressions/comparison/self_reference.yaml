scenarios: [comparison_input.yaml]
controllers:
  - {label: a}
