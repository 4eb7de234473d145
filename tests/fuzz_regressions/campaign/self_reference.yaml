# A campaign whose base is itself: refused (a campaign is not a scenario), never a loop.
base: campaign_input.yaml
grid:
  duration: [0.1]
