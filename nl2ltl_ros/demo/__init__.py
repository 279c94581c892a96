"""``nl2ltl-ros demo``: train the embedded drone model once, run the nodes, plan a few commands."""
