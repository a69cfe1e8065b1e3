"""Architectures: a candidate powertrain as library rows and as its vehicle-spec/1 document,
the builder, the comparison page and the FASTSim import."""
