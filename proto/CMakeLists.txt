# (filled in by the proto work)
