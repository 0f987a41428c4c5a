// Placeholder until the CLI lands.
int GosMain(int, char**) { return 0; }
