# BAD: an empty document: nothing but this comment
