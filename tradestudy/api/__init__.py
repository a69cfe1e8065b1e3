"""REST API of the tradestudy app: library, architectures, studies, runs, risk, trade-off."""
