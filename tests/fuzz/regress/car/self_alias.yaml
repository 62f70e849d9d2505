vehicle: &a [*a, *a]
