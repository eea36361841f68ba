"""What the operator sees and does: the live view (a Foxglove server of the running graph), and the
guidance a DP operator reads."""
