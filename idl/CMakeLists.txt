# placeholder: message types are added by the foundation work
