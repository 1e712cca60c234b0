# A roadmap state: a stable id and a position in the roadmap's frame (m).
int32 id
float64 x
float64 y
