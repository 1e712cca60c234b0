# An undirected roadmap edge between two state ids (named from_id/to_id: "from" is a Python keyword).
int32 from_id
int32 to_id
float64 length_m
