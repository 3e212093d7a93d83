# runtime: the gouge command
