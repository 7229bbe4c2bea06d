# owned by its component; filled in as the component lands
