"""Scene files in: the YAML and DSL front ends, their spanned tree, validation into the immutable model, schema and fmt."""
