/* The start-up benchmark's baseline: a C program that does nothing. */
int main(void) { return 0; }
