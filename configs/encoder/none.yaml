# Image encoder (for the vision student): none.
name: none
