# No logging service; checkpoints and the resolved config are still written to the run dir.
type: none
