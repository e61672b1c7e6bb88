# Safety guard that may take over from the policy during evaluation: none.
name: none
