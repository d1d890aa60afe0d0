"""Speed and accuracy benchmarks; they print figures, they are not timed tests."""
