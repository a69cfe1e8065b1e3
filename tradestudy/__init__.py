"""Trade studies: the component library, architectures, studies and runs, risk and trade-off."""
