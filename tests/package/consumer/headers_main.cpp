// The other sources of consumer_headers each include one installed header; this one only
// gives the program its entry point.
int main() { return 0; }
