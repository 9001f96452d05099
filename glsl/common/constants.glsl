// Shared constants (C++: src/core/conventions.h).
const float PI = 3.14159265358979323846;
