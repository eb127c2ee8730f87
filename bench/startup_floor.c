/* The floor of bench_startup: a C program that does nothing, linked with
 * libc alone, so the time it takes to start is the system's own. */
int main(void) { return 0; }
