# faceover-studio, the operator's Qt application, is a later issue; nothing is built here yet.
