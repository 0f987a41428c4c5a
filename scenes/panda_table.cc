// Placeholder until the panda_table scene lands.
