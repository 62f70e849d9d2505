vehicle: *nothing
