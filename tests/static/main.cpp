// The static tests are checked by the compiler; running them does nothing.
int main() { return 0; }
