scenarios: [fig15a_module1.yaml]
controllers:
  - {label: "../../x"}
  - {label: ""}
