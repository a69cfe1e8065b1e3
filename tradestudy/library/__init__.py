"""The library: the drive units, bodies, batteries and drive cycles architectures use."""
