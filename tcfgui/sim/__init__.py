"""The simulated work cell (Qt-free): hidden tools, spike, error models, exercises."""
