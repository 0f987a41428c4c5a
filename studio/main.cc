int GosMain(int, char**);
int main(int argc, char** argv) { return GosMain(argc, argv); }
